# conav-server's configuration in the cluster (keys as in deploy/server.yaml). The database
# password is not here: libpq reads PGPASSWORD, set from the Secret.
apiVersion: v1
kind: ConfigMap
metadata:
  name: conav-server-config
  namespace: conav
data:
  server.yaml: |
    listen: 0.0.0.0:50051
    metrics_listen: 0.0.0.0:9464
    log_level: info
    store: postgresql://conav@postgres.conav.svc.cluster.local:5432/conav
    tls:
      cert: /etc/conav/secrets/tls.crt
      key: /etc/conav/secrets/tls.key
    auth:
      api_keys_file: /etc/conav/secrets/api_keys
      trusted_proxies: []
    server:
      planner_threads: 2
      lease_s: 1.0
      replica_name: ""            # The pod's name (its host name).
      session_idle_ttl_s: 3600
