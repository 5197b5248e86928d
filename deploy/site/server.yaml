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
