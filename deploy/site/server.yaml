# conav-server at a site: the configuration deploy/systemd/conav-server.service runs
# (`conav-server --config /etc/conav/server.yaml`). Keys as in deploy/server.yaml, which
# documents each; only what differs from the built-in default is here.
listen: 0.0.0.0:50051            # Every interface: so TLS and API keys below (no `insecure`).
metrics_listen: 127.0.0.1:9464   # Scraped on the host (or through its own proxy).
log_level: info

# Sessions survive restarts (upgrades, crashes): one SQLite file, written from the server's
# store thread. Several servers share sessions only through PostgreSQL
# (store: postgresql://conav@DB:5432/conav; see README, "How a site grows").
store: sqlite:///var/lib/conav/sessions.db
# The operator page on the host only: reach it through an SSH tunnel or a TLS proxy.
http_listen: 127.0.0.1:8080
recording:
  dir: /var/lib/conav/recordings   # Made by the unit (StateDirectory); sessions created
                                   # with `record` only.
  max_file_mb: 2000

tls:
  cert: /etc/conav/tls/server.crt
  key: /etc/conav/tls/server.key
  client_ca: ""                  # Set to require client certificates (mutual TLS).

auth:
  api_keys_file: /etc/conav/api_keys   # "NAME ROLE KEY" lines; mode 0600, owner conav.
  trusted_proxies: []

server:
  planner_threads: 2             # One per core the planner may use.
  session_idle_ttl_s: 3600       # Sessions with no stream this long are deleted from the store.
