# conav on Kubernetes: `kubectl apply -f deploy/k8s/`. Several conav-server replicas share
# sessions through a PostgreSQL database run outside these files (a managed one, or an
# operator's); Envoy in front routes each session's calls to one replica by a ring hash on
# x-conav-session. Checked by tests/deploy (parsed, cross-referenced); no cluster ran them.
apiVersion: v1
kind: Namespace
metadata:
  name: conav
