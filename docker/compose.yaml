# Eyrie behind a cell controller: `docker compose -f docker/compose.yaml up -d`.
# The health check is the image's own (`eyrie healthcheck`, no curl in the image).
services:
  eyrie:
    build:
      context: ..
      dockerfile: docker/Dockerfile
    image: eyrie:0.1.0
    ports:
      - "8080:8080"
    environment:
      EYRIE_BIND: 0.0.0.0:8080
      EYRIE_LOG_FORMAT: json
      RUST_LOG: info
    healthcheck:
      test: ["CMD", "eyrie", "healthcheck"]
      interval: 10s
      timeout: 3s
      start_period: 5s
      retries: 3
    restart: unless-stopped
    stop_signal: SIGTERM
    stop_grace_period: 35s   # > EYRIE_SHUTDOWN_GRACE_SECS (30 s) so jobs drain
    init: true
    read_only: true
    cap_drop: [ALL]
    security_opt:
      - no-new-privileges:true
    deploy:
      resources:
        limits:
          cpus: "2.0"
          memory: 1g
          pids: 256
        reservations:
          cpus: "0.5"
          memory: 128m
    logging:
      driver: json-file
      options:
        max-size: "10m"
        max-file: "3"
