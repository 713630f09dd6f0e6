# Cortex-M images (make arm) and on-target tests (make test-target): in progress
