# The replicas. Readiness and liveness ask the server's gRPC health service (conav-ctl health
# over TLS: Kubernetes' own gRPC probe speaks no TLS). A pod that is killed loses nothing:
# its sessions' leases expire within server.lease_s and another replica takes them.
apiVersion: apps/v1
kind: Deployment
metadata:
  name: conav-server
  namespace: conav
  labels:
    app: conav-server
spec:
  replicas: 3
  selector:
    matchLabels:
      app: conav-server
  strategy:
    type: RollingUpdate
    rollingUpdate:
      maxUnavailable: 1
      maxSurge: 1
  template:
    metadata:
      labels:
        app: conav-server
    spec:
      terminationGracePeriodSeconds: 15
      securityContext:
        runAsNonRoot: true
        runAsUser: 999
        runAsGroup: 999
        fsGroup: 999
        seccompProfile:
          type: RuntimeDefault
      containers:
        - name: conav-server
          image: conav-server:latest   # Built from deploy/container/Containerfile.
          args: ["--config", "/etc/conav/config/server.yaml"]
          ports:
            - name: grpc
              containerPort: 50051
            - name: metrics
              containerPort: 9464
          env:
            - name: PGPASSWORD
              valueFrom:
                secretKeyRef:
                  name: conav-secrets
                  key: pgpassword
          readinessProbe:
            exec:
              command: ["/usr/local/bin/conav-ctl", "--server", "localhost:50051",
                        "--tls-ca", "/etc/conav/secrets/ca.crt", "health"]
            periodSeconds: 2
            timeoutSeconds: 2
            failureThreshold: 2
          livenessProbe:
            exec:
              command: ["/usr/local/bin/conav-ctl", "--server", "localhost:50051",
                        "--tls-ca", "/etc/conav/secrets/ca.crt", "health"]
            initialDelaySeconds: 10
            periodSeconds: 10
            timeoutSeconds: 3
            failureThreshold: 3
          resources:
            requests:
              cpu: "1"
              memory: 512Mi
            limits:
              cpu: "2"
              memory: 2Gi
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            capabilities:
              drop: ["ALL"]
          volumeMounts:
            - name: config
              mountPath: /etc/conav/config
              readOnly: true
            - name: secrets
              mountPath: /etc/conav/secrets
              readOnly: true
      volumes:
        - name: config
          configMap:
            name: conav-server-config
        - name: secrets
          secret:
            secretName: conav-secrets
            defaultMode: 0400
