# Runtime demo: talker -> listener composed in one process, lockstep simulated time.
# Run: build/bin/hyfcq run config/systems/diagnostics.yaml   (inside tools/netns-run)
name: diagnostics
executor: lockstep      # simulated time, reproducible, as fast as the CPU allows
rate: 1.0               # paced to wall time so the output is readable; 0 = flat out
duration_s: 3.0
components:
  - name: talker
    plugin: talker
    params: {rate_hz: 20, payload_bytes: 64}
    log_level: info
  - name: listener
    plugin: listener
    params: {status_period_s: 0.5}
