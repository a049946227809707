# openapi-python-client's settings for the generated client (see regenerate.sh).
project_name_override: pomdp-coder-client
package_name_override: pomdp_coder_client
post_hooks: []
# The figure is SVG text: read it as text like the CSV and Markdown files.
content_type_overrides:
  image/svg+xml: text/plain
