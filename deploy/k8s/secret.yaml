# Keys and certificates: replace every value before applying (or create the Secret with
# `kubectl create secret generic conav-secrets --from-file=...`). Never commit real ones.
apiVersion: v1
kind: Secret
metadata:
  name: conav-secrets
  namespace: conav
type: Opaque
stringData:
  api_keys: |
    admin admin REPLACE_WITH_A_LONG_RANDOM_KEY
  tls.crt: REPLACE_WITH_THE_SERVER_CERTIFICATE_CHAIN_PEM
  tls.key: REPLACE_WITH_THE_SERVER_PRIVATE_KEY_PEM
  ca.crt: REPLACE_WITH_THE_CA_CERTIFICATE_PEM
  pgpassword: REPLACE_WITH_THE_DATABASE_PASSWORD
