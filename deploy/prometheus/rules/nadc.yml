# Recording and alerting rules on the health monitor's series (services/health_monitor,
# monitor_view.cpp). Checked by `promtool check rules`; their behaviour is tested by
# `promtool test rules` on synthetic series (nadc_test.yml, run by tests/compose).
groups:
  - name: nadc-recording
    rules:
      # The mean NIS over the last 30 s, of every sample (a counter ratio, not the newest
      # sample at each scrape): 2 for a consistent filter (chi-square, 2 dof).
      - record: nadc:nis_mean:30s
        expr: >
          rate(nadc_nis_sum_total[30s])
            / (rate(nadc_diagnostics_samples_total[30s]) > 0)
      # Deadline misses per second over the last minute (RobotState, Reference, WheelTorque).
      - record: nadc:deadline_missed:rate1m
        expr: rate(nadc_deadline_missed_total[1m])

  - name: nadc-alerts
    rules:
      # The band is the 99.9 % interval of the mean of 30 independent chi2(2) samples, chi2(60)/30
      # = [1.01, 3.42]: the innovations of a closed adaptive loop are correlated, so the 600
      # samples of 30 s (at 20 Hz) are taken as worth one independent sample per second. Below
      # it the filter claims less than it knows (P too large); above it, more (P too small, or
      # the robot changed).
      - alert: NadcNisOutOfBand
        expr: nadc:nis_mean:30s < 1.0 or nadc:nis_mean:30s > 3.4
        for: 30s
        labels:
          severity: warning
        annotations:
          summary: "robot {{ $labels.robot }}: estimator inconsistent (mean NIS {{ $value | printf \"%.3g\" }} over 30 s, band 1.0-3.4)"

      - alert: NadcDeadlineMissed
        expr: increase(nadc_deadline_missed_total[1m]) > 0
        labels:
          severity: warning
        annotations:
          summary: "robot {{ $labels.robot }}: {{ $value | printf \"%.0f\" }} DDS deadline misses in the last minute"

      # 2 s: nadc's estimator is DEGRADED for about 6 s after the paper's disturbance (it
      # adapts in seconds); with a scrape and an evaluation every 2 s an alert that must hold
      # for F seconds fires for every state of F + 2 s or longer (4 s would need 6 s).
      - alert: NadcRobotDegraded
        expr: nadc_health_state == 1
        for: 2s
        labels:
          severity: warning
        annotations:
          summary: "robot {{ $labels.robot }}: health DEGRADED (reasons on the monitor's /healthz)"

      - alert: NadcRobotFault
        expr: nadc_health_state == 2
        labels:
          severity: critical
        annotations:
          summary: "robot {{ $labels.robot }}: health FAULT (reasons on the monitor's /healthz)"

      - alert: NadcRobotStale
        expr: nadc_robot_condition == 3
        labels:
          severity: critical
        annotations:
          summary: "robot {{ $labels.robot }}: STALE, no data for {{ with printf \"nadc_robot_data_age_seconds{robot='%s'}\" $labels.robot | query }}{{ . | first | value | printf \"%.0f\" }}{{ end }} s"

      - alert: NadcControllerOwnerChanged
        expr: increase(nadc_controller_owner_changes_total[1m]) > 0
        labels:
          severity: warning
        annotations:
          summary: "robot {{ $labels.robot }}: its commands came from another controller in the last minute ({{ $value | printf \"%.0f\" }} owner changes)"

      - alert: NadcServiceFault
        expr: nadc_service_health_state == 2
        labels:
          severity: critical
        annotations:
          summary: "robot {{ $labels.robot }}: service {{ $labels.service }} in FAULT (silent, gone or not alive)"

      - alert: NadcMonitorDown
        expr: up{job="nadc-monitor"} == 0
        for: 10s
        labels:
          severity: critical
        annotations:
          summary: "the health monitor {{ $labels.instance }} does not answer its scrape"
