tls:
  cert: a
  key: b
auth:
  trusted_proxies: [1.2.3.4]
