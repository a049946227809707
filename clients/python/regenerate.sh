#!/usr/bin/env bash
# Regenerates the Python client from the server's OpenAPI document: writes clients/openapi.json
# (`pomdp-coder openapi`), then runs openapi-python-client (pinned, in a virtual environment of
# its own under target/) into clients/python/pomdp-coder-client. Commit both; a test checks that
# clients/openapi.json is the server's current document.
set -euo pipefail
cd "$(dirname "$0")/../.."
cargo run -q --bin pomdp-coder -- openapi > clients/openapi.json
venv=target/client-generator
if [ ! -x "$venv/bin/openapi-python-client" ]; then
  python3 -m venv "$venv"
  "$venv/bin/pip" install -q "openapi-python-client==0.29.1"
fi
"$venv/bin/openapi-python-client" generate --path clients/openapi.json \
  --config clients/python/config.yml --meta setup --fail-on-warning \
  --output-path clients/python/pomdp-coder-client --overwrite
