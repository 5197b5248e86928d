# A site's parts on loopback, for the scripts that start one (sourced, bash):
# tests/chaos/chaos_run.sh and tests/benchmarks/site_load.sh. Run from the source folder.
#
#   site_tools NAME        sets pg (PostgreSQL's server binaries); a line and exit 2, naming
#                          the caller, when they or nginx are missing
#   as_pg CMD...           CMD as user postgres when run as root
#   free_port              a free loopback TCP port
#   site_folder DIR        DIR made usable by postgres and nginx's unprivileged workers
#   site_pg_init DIR PORT  a database cluster in DIR/pg serving 127.0.0.1:PORT (its socket
#                          and log in DIR), started, with the database conav of user conav
#   site_pg_start DIR PORT starts it again (after a kill)
#   site_nginx DIR LISTEN PORT...  DIR/conav.conf (deploy/nginx/conav.conf with these
#                          loopback replicas and listen port) and DIR/nginx.conf around it

site_tools() {
  pg=$(ls -d /usr/lib/postgresql/*/bin 2>/dev/null | sort -V | tail -n 1)
  [ -x "$pg/pg_ctl" ] || { echo "$1: no PostgreSQL server (deploy/install-deps.sh)" >&2; exit 2; }
  [ -x /usr/sbin/nginx ] || { echo "$1: no nginx (deploy/install-deps.sh)" >&2; exit 2; }
}
as_pg() { if [ "$(id -u)" = 0 ]; then runuser -u postgres -- "$@"; else "$@"; fi; }
free_port() { python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'; }
site_folder() {
  if [ "$(id -u)" = 0 ]; then chown postgres: "$1"; fi
  chmod 0777 "$1"  # PostgreSQL's socket and nginx's workers (unprivileged) are in it too.
}
site_pg_start() {
  as_pg "$pg/pg_ctl" -D "$1/pg" -l "$1/pg.log" -w -t 30 \
    -o "-p $2 -k $1 -c listen_addresses=127.0.0.1" start > /dev/null
}
site_pg_init() {
  as_pg "$pg/initdb" -D "$1/pg" -A trust -U conav --no-sync > /dev/null
  site_pg_start "$1" "$2"
  "$pg/createdb" -h 127.0.0.1 -p "$2" -U conav conav
}
site_nginx() {
  python3 - "$@" << 'PY'
import re, sys
out, listen, *ports = sys.argv[1:]
site = open("deploy/nginx/conav.conf").read()
options = re.search(r"\n    server [^ ]+ ([^;]+);", site).group(1)  # The deployed health checks.
servers = "".join(f"    server 127.0.0.1:{p} {options};\n" for p in ports)
site = re.sub(r"# replicas begin\n(.|\n)*# replicas end\n", "# replicas begin\n" + servers + "    # replicas end\n", site)
site = site.replace("listen 50050 http2;", f"listen 127.0.0.1:{listen} http2;")
open(f"{out}/conav.conf", "w").write(site)
temp = "".join(f"  {k}_temp_path {out}/{k};\n" for k in ["client_body", "proxy", "fastcgi", "uwsgi", "scgi"])
open(f"{out}/nginx.conf", "w").write(
    f"pid {out}/nginx.pid;\nerror_log {out}/nginx-error.log info;\nevents {{ worker_connections 4096; }}\n"
    f"http {{\n  access_log {out}/nginx-access.log;\n{temp}  include {out}/conav.conf;\n}}\n")
PY
}
