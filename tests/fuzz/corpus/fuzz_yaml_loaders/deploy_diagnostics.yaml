# Multi-process runtime demo: talker and listener as separate processes that discover each
# other over DDS (localhost only). Run inside a private namespace:
#   tools/netns-run build/bin/hyfcq launch deploy/diagnostics.yaml
stop_timeout_s: 5
processes:
  - name: listener
    component: listener
    restart: on-failure
  - name: talker
    component: talker
    params: ../config/talker.yaml
    start_delay_s: 0.5
    restart: on-failure
    max_restarts: 3
