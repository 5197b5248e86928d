# A drain or an upgrade takes one replica at a time: its sessions move, the others serve on.
apiVersion: policy/v1
kind: PodDisruptionBudget
metadata:
  name: conav-server
  namespace: conav
spec:
  minAvailable: 2
  selector:
    matchLabels:
      app: conav-server
