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

  # Scale-out (`--profile scaleout`): three replicas share their jobs through Redis. Any replica
  # answers for any job; a replica that dies loses nothing (another takes its job after the
  # lease). Put them behind the cell network's load balancer (ports 8081-8083 here).
  redis:
    profiles: [scaleout]
    image: redis:7-alpine
    command: ["redis-server", "--appendonly", "yes", "--maxmemory-policy", "noeviction", "--save", ""]
    volumes:
      - redis-data:/data
    healthcheck:
      test: ["CMD", "redis-cli", "ping"]
      interval: 5s
      timeout: 2s
      retries: 5
    restart: unless-stopped

  replica-1: &replica
    profiles: [scaleout]
    image: eyrie:0.1.0
    depends_on:
      redis:
        condition: service_healthy
    ports:
      - "8081:8080"
    environment:
      EYRIE_BIND: 0.0.0.0:8080
      EYRIE_LOG_FORMAT: json
      EYRIE_STORE: redis://redis:6379/0
      EYRIE_LEASE_MS: "15000"
      EYRIE_HEARTBEAT_MS: "5000"
      EYRIE_MAX_ATTEMPTS: "3"
      RUST_LOG: info
    healthcheck:
      test: ["CMD", "eyrie", "healthcheck"]
      interval: 10s
      timeout: 3s
      start_period: 5s
      retries: 3
    restart: unless-stopped
    stop_signal: SIGTERM
    stop_grace_period: 35s
    init: true
    read_only: true
    cap_drop: [ALL]
    security_opt:
      - no-new-privileges:true

  replica-2:
    <<: *replica
    ports:
      - "8082:8080"

  replica-3:
    <<: *replica
    ports:
      - "8083:8080"

volumes:
  redis-data:
