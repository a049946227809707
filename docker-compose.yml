# A lab deployment: the server with its data on a named volume, and (profile `llm`) an
# OpenAI-compatible local LLM server. Not run on the development machines (no Docker engine).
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
    restart: unless-stopped

  llm:
    image: ollama/ollama:latest
    profiles: ["llm"]
    volumes:
      - ollama-models:/root/.ollama
    restart: unless-stopped

volumes:
  pomdp-data:
  ollama-models:
