# Parameters of the diagnostic talker (see `build/bin/hyfcq component describe talker`).
rate_hz: 20
payload_bytes: 64
