# Prometheus for the nadc compose deployment (profile "observability"): it scrapes the health
# monitor's /metrics (services/health_monitor, series nadc_*) and evaluates the recording and
# alerting rules of rules/nadc.yml. Checked by `promtool check config` (tests/compose).
#
#   docker-compose -f deploy/docker-compose.yml --profile observability up -d
#   curl -s http://127.0.0.1:9090/api/v1/alerts          # Prometheus, published on the host
#
# 2 s intervals: one robot's monitor is a few hundred series, and an alert's `for` of a few
# seconds then means a few evaluations.
global:
  scrape_interval: 2s
  scrape_timeout: 1s
  evaluation_interval: 2s

rule_files:
  - /etc/nadc/prometheus/rules/*.yml

scrape_configs:
  - job_name: nadc-monitor
    static_configs:
      - targets: [monitor:9464]
