# The Prometheus server of the compose deployment (profile "observability"), Debian 12's own
# package, with nadc's configuration and rules. The build context is the repository root:
#   docker build -f deploy/prometheus/Dockerfile -t nadc/prometheus .
# PROMETHEUS_BASE: the base image (default debian:bookworm-slim). The packages of packages.txt
# are installed with apt only when the base lacks them: on a base prepared with them, as the
# compose test does offline, nothing is installed and no network is needed.
ARG PROMETHEUS_BASE=debian:bookworm-slim
FROM ${PROMETHEUS_BASE}
COPY scripts/packages.sh deploy/prometheus/packages.txt /usr/local/share/nadc/
RUN /usr/local/share/nadc/packages.sh --install /usr/local/share/nadc/packages.txt \
 && rm -rf /var/lib/apt/lists/*
COPY deploy/prometheus/prometheus.yml /etc/nadc/prometheus/prometheus.yml
COPY deploy/prometheus/rules/ /etc/nadc/prometheus/rules/
COPY deploy/prometheus/tests/ /etc/nadc/prometheus/tests/
# The package's system user; the time series live in /var/lib/prometheus (a volume).
USER prometheus
WORKDIR /var/lib/prometheus
EXPOSE 9090
ENTRYPOINT ["/usr/bin/prometheus"]
CMD ["--config.file=/etc/nadc/prometheus/prometheus.yml", \
     "--storage.tsdb.path=/var/lib/prometheus/metrics2", \
     "--storage.tsdb.retention.time=7d", \
     "--web.listen-address=:9090"]
