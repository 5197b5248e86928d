# Envoy in front of the replicas: a ring hash on x-conav-session (one session, one replica;
# losing a replica moves only its sessions), active gRPC health checks and outlier ejection,
# hour-long streams. It re-resolves the headless Service, so scaled replicas join the ring
# (Debian's nginx resolves upstreams only when it loads its config: deploy/nginx/conav.conf is
# for fixed hosts). TLS ends here and starts again to the replicas.
apiVersion: v1
kind: ConfigMap
metadata:
  name: conav-proxy-config
  namespace: conav
data:
  envoy.yaml: |
    static_resources:
      listeners:
        - name: grpc
          address:
            socket_address: {address: 0.0.0.0, port_value: 50050}
          filter_chains:
            - filters:
                - name: envoy.filters.network.http_connection_manager
                  typed_config:
                    "@type": type.googleapis.com/envoy.extensions.filters.network.http_connection_manager.v3.HttpConnectionManager
                    stat_prefix: conav
                    codec_type: HTTP2
                    stream_idle_timeout: 3600s
                    route_config:
                      name: conav
                      virtual_hosts:
                        - name: conav
                          domains: ["*"]
                          routes:
                            - match: {prefix: "/"}
                              route:
                                cluster: conav_replicas
                                timeout: 0s
                                hash_policy:
                                  - header: {header_name: x-conav-session}
                    http_filters:
                      - name: envoy.filters.http.router
                        typed_config:
                          "@type": type.googleapis.com/envoy.extensions.filters.http.router.v3.Router
              transport_socket:
                name: envoy.transport_sockets.tls
                typed_config:
                  "@type": type.googleapis.com/envoy.extensions.transport_sockets.tls.v3.DownstreamTlsContext
                  common_tls_context:
                    alpn_protocols: ["h2"]
                    tls_certificates:
                      - certificate_chain: {filename: /etc/conav/secrets/tls.crt}
                        private_key: {filename: /etc/conav/secrets/tls.key}
      clusters:
        - name: conav_replicas
          type: STRICT_DNS
          dns_refresh_rate: 5s
          lb_policy: RING_HASH
          connect_timeout: 1s
          typed_extension_protocol_options:
            envoy.extensions.upstreams.http.v3.HttpProtocolOptions:
              "@type": type.googleapis.com/envoy.extensions.upstreams.http.v3.HttpProtocolOptions
              explicit_http_config:
                http2_protocol_options: {}
          load_assignment:
            cluster_name: conav_replicas
            endpoints:
              - lb_endpoints:
                  - endpoint:
                      address:
                        socket_address:
                          address: conav-server.conav.svc.cluster.local
                          port_value: 50051
          health_checks:
            - timeout: 1s
              interval: 2s
              unhealthy_threshold: 2
              healthy_threshold: 1
              grpc_health_check: {service_name: conav.v1.CoNav}
          outlier_detection:
            consecutive_5xx: 1
            base_ejection_time: 10s
          transport_socket:
            name: envoy.transport_sockets.tls
            typed_config:
              "@type": type.googleapis.com/envoy.extensions.transport_sockets.tls.v3.UpstreamTlsContext
              common_tls_context:
                alpn_protocols: ["h2"]
                validation_context:
                  trusted_ca: {filename: /etc/conav/secrets/ca.crt}
---
apiVersion: apps/v1
kind: Deployment
metadata:
  name: conav-proxy
  namespace: conav
  labels:
    app: conav-proxy
spec:
  replicas: 2
  selector:
    matchLabels:
      app: conav-proxy
  template:
    metadata:
      labels:
        app: conav-proxy
    spec:
      securityContext:
        runAsNonRoot: true
        runAsUser: 101
      containers:
        - name: envoy
          image: envoyproxy/envoy:v1.31-latest
          args: ["-c", "/etc/envoy/envoy.yaml"]
          ports:
            - name: grpc
              containerPort: 50050
          readinessProbe:
            tcpSocket:
              port: grpc
            periodSeconds: 2
          livenessProbe:
            tcpSocket:
              port: grpc
            periodSeconds: 10
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            capabilities:
              drop: ["ALL"]
          volumeMounts:
            - name: config
              mountPath: /etc/envoy
              readOnly: true
            - name: secrets
              mountPath: /etc/conav/secrets
              readOnly: true
      volumes:
        - name: config
          configMap:
            name: conav-proxy-config
        - name: secrets
          secret:
            secretName: conav-secrets
---
apiVersion: v1
kind: Service
metadata:
  name: conav-proxy
  namespace: conav
spec:
  type: LoadBalancer
  selector:
    app: conav-proxy
  ports:
    - name: grpc
      port: 50050
      targetPort: grpc
