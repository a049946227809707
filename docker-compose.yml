# A lab deployment: the server with its data on a named volume (SQLite), (profile `llm`) an
# OpenAI-compatible local LLM server, and (profile `postgres`) PostgreSQL 15 with a server that
# keeps everything there and worker processes that play experiment cells from it:
# `docker compose --profile postgres up -d --scale worker=3` serves on port 8090 with three
# workers. Not run on the development machines (no Docker engine); see the README.
services:
  server:
    build: .
    ports:
      - "8080:8080"
    volumes:
      - pomdp-data:/data
    environment:
      POMDP_CODER_ADDR: "0.0.0.0:8080"
      POMDP_CODER_DATA: /data
      RUST_LOG: "${RUST_LOG:-info}"
      POMDP_CODER_LOG_FORMAT: "${POMDP_CODER_LOG_FORMAT:-json}"
      # The `openai` proposer of learning runs: the Ollama service below (profile `llm`), or any
      # OpenAI-compatible endpoint. Users and tokens: `docker compose exec server pomdp-coder
      # admin create-user NAME`.
      LLM_BASE_URL: "${LLM_BASE_URL:-http://llm:11434/v1}"
      LLM_MODEL: "${LLM_MODEL:-qwen2.5-coder:7b}"
      LLM_API_KEY: "${LLM_API_KEY:-}"
    healthcheck:
      test: ["CMD", "curl", "-fsS", "http://127.0.0.1:8080/healthz"]
      interval: 10s
      timeout: 3s
      retries: 6
      start_period: 30s
    restart: unless-stopped

  # The same server on PostgreSQL: what several machines' servers point at (their caches stay in
  # each one's own data volume).
  lab-server:
    build: .
    profiles: ["postgres"]
    ports:
      - "8090:8080"
    volumes:
      - pomdp-lab-cache:/data
    environment:
      POMDP_CODER_ADDR: "0.0.0.0:8080"
      POMDP_CODER_DATA: /data
      POMDP_CODER_DATABASE_URL: "postgres://pomdp:${POSTGRES_PASSWORD:-pomdp}@postgres:5432/pomdp"
      RUST_LOG: "${RUST_LOG:-info}"
      POMDP_CODER_LOG_FORMAT: "${POMDP_CODER_LOG_FORMAT:-json}"
      LLM_BASE_URL: "${LLM_BASE_URL:-http://llm:11434/v1}"
      LLM_MODEL: "${LLM_MODEL:-qwen2.5-coder:7b}"
      LLM_API_KEY: "${LLM_API_KEY:-}"
    depends_on:
      postgres:
        condition: service_healthy
    healthcheck:
      test: ["CMD", "curl", "-fsS", "http://127.0.0.1:8080/healthz"]
      interval: 10s
      timeout: 3s
      retries: 6
      start_period: 30s
    restart: unless-stopped

  # Workers: play the experiment cells queued in the database (`--scale worker=N`); each has
  # its own caches. The server plays cells too; `POMDP_CODER_NO_WORK: "true"` there leaves them
  # to the workers.
  worker:
    build: .
    profiles: ["postgres"]
    command: ["pomdp-coder", "worker"]
    volumes:
      - /data
    environment:
      POMDP_CODER_DATA: /data
      POMDP_CODER_DATABASE_URL: "postgres://pomdp:${POSTGRES_PASSWORD:-pomdp}@postgres:5432/pomdp"
      RUST_LOG: "${RUST_LOG:-info}"
      POMDP_CODER_LOG_FORMAT: "${POMDP_CODER_LOG_FORMAT:-json}"
      LLM_BASE_URL: "${LLM_BASE_URL:-http://llm:11434/v1}"
      LLM_MODEL: "${LLM_MODEL:-qwen2.5-coder:7b}"
      LLM_API_KEY: "${LLM_API_KEY:-}"
    depends_on:
      # The server migrates the database; a worker refuses one at another migration.
      lab-server:
        condition: service_healthy
    healthcheck:
      # A worker serves no HTTP: healthy while its process runs.
      test: ["CMD-SHELL", "kill -0 1"]
      interval: 10s
      timeout: 3s
      retries: 3
    restart: unless-stopped

  postgres:
    image: postgres:15
    profiles: ["postgres"]
    environment:
      POSTGRES_USER: pomdp
      POSTGRES_PASSWORD: "${POSTGRES_PASSWORD:-pomdp}"
      POSTGRES_DB: pomdp
    volumes:
      - pomdp-postgres:/var/lib/postgresql/data
    healthcheck:
      test: ["CMD-SHELL", "pg_isready -U pomdp -d pomdp"]
      interval: 5s
      timeout: 3s
      retries: 12
    restart: unless-stopped

  llm:
    image: ollama/ollama:latest
    profiles: ["llm"]
    volumes:
      - ollama-models:/root/.ollama
    restart: unless-stopped

volumes:
  pomdp-data:
  pomdp-lab-cache:
  pomdp-postgres:
  ollama-models:
