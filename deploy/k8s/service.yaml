# Headless: the proxy resolves every replica's address (it hashes sessions over them itself).
apiVersion: v1
kind: Service
metadata:
  name: conav-server
  namespace: conav
spec:
  clusterIP: None
  selector:
    app: conav-server
  ports:
    - name: grpc
      port: 50051
      targetPort: grpc
    - name: metrics
      port: 9464
      targetPort: metrics
