# conav-server's configuration: `conav-server --config deploy/server.yaml`.
# This file is exactly the built-in default (a test holds it so). Flags override:
# --listen, --metrics-listen, --http-listen, --store.
listen: 127.0.0.1:50051          # gRPC; port 0 picks a free port (printed at start).
metrics_listen: 127.0.0.1:9464   # Prometheus text at /metrics; empty for none.
log_level: info                  # trace, debug, info, warn, error.
# Off a loopback address the server serves only over TLS and with API keys, unless this says
# true (a trusted network behind its own protection). It says why in one line when it refuses.
insecure: false
# Where sessions outlive the process (a restart, a crash): sqlite:///PATH (one file, WAL mode;
# a single server) or postgresql://USER@HOST:PORT/DB (several servers sharing sessions).
# Empty: sessions live in this process only. deploy/site/server.yaml names a SQLite file.
store: ""
# The operator page (a browser's live view of sessions, README "Operator page"): host:port,
# port 0 picks a free port (printed on the second line at start). Empty: no page. It has no TLS
# of its own: off loopback only with insecure: true (put a TLS proxy in front instead).
http_listen: ""

# The live Foxglove WebSocket endpoint (README "Open it in Foxglove"): sessions as Foxglove's
# 3-D and plot panels draw them. Port 0 picks a free port (printed at start). Empty: none. Its
# protocol has no credentials: every session is visible to whoever connects, so it is served
# on loopback only (reach it through an SSH tunnel) unless insecure: true.
foxglove_listen: ""

recording:                       # MCAP files of sessions (README "Recordings").
  dir: ""                        # Where they go (an existing, writable folder); empty: none.
  all_sessions: false            # Record every session; false: those created with `record`.
  snapshot_hz: 20                # Session snapshots per second in the file (0 < hz <= 1000).
  camera_fps: 5                  # The robot's camera frames kept per second (0 < fps <= 30).
  max_file_mb: 0                 # A recording stops past this size (a log line); 0: no limit.
  profile: conav                 # conav: conav's protobuf messages; ros2: what `ros2 bag` reads
                                 # (CDR, ros2msg schemas; docs/operator-page-and-recordings.md).
  cmd_vel_type: twist            # ros2: /cmd_vel as twist or twist-stamped (the robot's type).

tls:                             # PEM files; all empty: plaintext (loopback only, see above).
  cert: ""                       # The server's certificate chain.
  key: ""                        # Its private key.
  client_ca: ""                  # Set: clients must present a certificate from this CA (mTLS).

auth:
  api_keys_file: ""              # One "NAME ROLE KEY" line per key (ROLE admin or operator);
                                 # empty: server-wide calls need no key (loopback only).
  trusted_proxies: []            # Peers whose x-forwarded-for names the real client (for the
                                 # throttle on repeated authentication failures).

server:
  planner_threads: 1             # Trees grow here, never on a stream's thread.
  planner_priority: idle         # normal|batch|idle: the planner's threads yield to the
                                 # streams (docs/threading.md measures each).
  background_priority: batch     # The same for the recorder, the store writer, the
                                 # operator page's thread and the metrics endpoint's.
  pilot_timeout_s: 0.2           # Pilot silent this long (since its last command arrived):
                                 # the robot is told zero twist. A command that arrives this
                                 # much later than its stream's fastest recent one (held up in
                                 # the link, e.g. by a cut) is answered "late" and never driven.
  robot_timeout_s: 0.5           # A robot that streamed, then fell silent this long, is lost:
                                 # the pilot's replies say robot_lost and carry no force.
  max_prediction_s: 1.0          # The most look-ahead a far station's predict_s gets: its
                                 # set-point is for where the robot will be when the pilot's
                                 # answer lands.
  max_sessions: 256
  max_tree_nodes: 50000          # The most a session may ask for.
  max_maps_per_key: 100          # Uploaded maps one API key may hold (DeleteMap frees them).
  session_idle_ttl_s: 3600       # A session with no stream attached this long expires.
  tree_cache_mb: 256             # Ready trees past this are dropped, least recently used
                                 # first (checked once a second); trees a session holds
                                 # are never dropped.
  max_queued_plans: 256          # Plans waiting for a planner thread (fair between API keys);
                                 # past it, CreateSession is RESOURCE_EXHAUSTED.
  max_sessions_per_key: 64       # Sessions one API key may hold open.
  max_watchers_per_session: 16   # Watch streams on one session.
  max_watchers: 256              # Watch streams in all.
  lease_s: 1.0                   # Several replicas on one PostgreSQL store: a replica's claim on
                                 # a session's streams lasts this long unless renewed (every
                                 # third of it while it serves); another replica takes the
                                 # session only after it expired or was released.
  replica_name: ""               # This server among replicas (x-conav-replica on every reply,
                                 # the leases); empty: the host name.

planner:                         # Defaults for every session (keys as in deploy/study.yaml).
  k_phi: 1.2
  k_delta: 3.0
  speed_beta: 0.4
  speed_lambda: 2
  edge_step_m: 0.05
  edge_tolerance_m: 0.05
  edge_heading_tolerance_rad: 0.35
  max_turn_per_step_rad: 0.1
  max_curvature_1pm: 10
  max_length_factor: 2
  clearance_m: 0.45
  max_extend_m: 1.0
  rewire_gamma: 12
  max_rewire_radius: 2.5
  nearest_candidates: 10
  max_nodes: 2000
  max_time_s: 30
  start_bias: 0.05
  seed: 1

guidance:
  k_f: 10
  p: 1.6
  q: 4
  d_safe_m2: 0.5
  robot_radius_m: 0         # > 0: counted with every obstacle's radius (buildings: docs/maps.md).
  max_speed_mps: 1.0
  speed_polygon_sides: 16
  use_obstacle_velocity: false
  lookahead_points: 20
  d_max_m: 0.6
  goal_tolerance_m: 0.15
  zero_command_mps: 1e-6
  k_v: 1
  k_omega: 1
  turn_toward_safe_velocity: false  # true: F_omega toward u_cbf (forward-only stations).
  max_force_n: 25                # Replies carry at most this force (N); the study never bounds it.
  cbf_lookahead_m: 0.1      # l, for sessions that ask for the look-ahead CBF (cbf_model).
  max_yaw_rate_radps: 2     # The look-ahead CBF's turn-rate limit: the robot's.
  braking_decel_mps2: 0.5  # Look-ahead CBF only: the braking margin (0: none).
  shield: false             # true: every session's pilot commands pass the CBF (a shield).
  shield_braking_decel_mps2: 0.15  # The look-ahead shield's margin; it counts obstacle velocities.
  shield_accel_mps2: 1.0    # The base's accelerations, as the shield's way-out check assumes.
  shield_yaw_accel_radps2: 4
  grid_range_m: 2.0         # Grid maps: the CBF sees the blocking cells this near the robot,
  grid_max_constraints: 16  # at most this many (the nearest in as many sectors around it).
