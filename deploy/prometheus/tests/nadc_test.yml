# `promtool test rules tests/nadc_test.yml`: the alerts of rules/nadc.yml on synthetic series
# of the health monitor, each fired and resolved at the times its expression and `for` give.
rule_files:
  - ../rules/nadc.yml
evaluation_interval: 2s

tests:
  # Robot 1 DEGRADED from t = 6 s to 14 s: pending at 6 s, firing once it held 2 s (8 s), gone
  # at 16 s. Robot 2 DEGRADED in one sample (6 s): pending, never firing.
  - interval: 2s
    input_series:
      - series: 'nadc_health_state{robot="1"}'
        values: '0 0 0 1 1 1 1 1 0 0 0'
      - series: 'nadc_health_state{robot="2"}'
        values: '0 0 0 1 0 0 0 0 0 0 0'
    alert_rule_test:
      - {eval_time: 6s, alertname: NadcRobotDegraded, exp_alerts: []}
      - eval_time: 8s
        alertname: NadcRobotDegraded
        exp_alerts:
          - exp_labels: {robot: "1", severity: warning}
            exp_annotations:
              summary: "robot 1: health DEGRADED (reasons on the monitor's /healthz)"
      - {eval_time: 16s, alertname: NadcRobotDegraded, exp_alerts: []}
      - {eval_time: 10s, alertname: NadcRobotFault, exp_alerts: []}

  # FAULT (2) fires at once and resolves with the state.
  - interval: 2s
    input_series:
      - series: 'nadc_health_state{robot="3"}'
        values: '0 2 2 0'
      - series: 'nadc_service_health_state{robot="3",service="controller"}'
        values: '0 2 2 0'
    alert_rule_test:
      - {eval_time: 0s, alertname: NadcRobotFault, exp_alerts: []}
      - eval_time: 2s
        alertname: NadcRobotFault
        exp_alerts:
          - exp_labels: {robot: "3", severity: critical}
            exp_annotations:
              summary: "robot 3: health FAULT (reasons on the monitor's /healthz)"
      - eval_time: 4s
        alertname: NadcServiceFault
        exp_alerts:
          - exp_labels: {robot: "3", service: controller, severity: critical}
            exp_annotations:
              summary: "robot 3: service controller in FAULT (silent, gone or not alive)"
      - {eval_time: 6s, alertname: NadcRobotFault, exp_alerts: []}
      - {eval_time: 6s, alertname: NadcServiceFault, exp_alerts: []}

  # 20 samples/s with NIS 2 each for 60 s, then NIS 10 each: consistent, then not. The 30 s mean
  # crosses 3.4 about 5 s after the change; the alert fires 30 s after that, with the mean of
  # the last 30 s (exactly 10 once the window holds only the new samples).
  - interval: 2s
    input_series:
      - series: 'nadc_diagnostics_samples_total{robot="1"}'
        values: '0+40x100'
      - series: 'nadc_nis_sum_total{robot="1"}'
        values: '0+80x30 2800+400x69'
    promql_expr_test:
      - expr: nadc:nis_mean:30s
        eval_time: 58s
        exp_samples:
          - {labels: 'nadc:nis_mean:30s{robot="1"}', value: 2}
      - expr: nadc:nis_mean:30s
        eval_time: 120s
        exp_samples:
          - {labels: 'nadc:nis_mean:30s{robot="1"}', value: 10}
    alert_rule_test:
      - {eval_time: 58s, alertname: NadcNisOutOfBand, exp_alerts: []}
      - {eval_time: 90s, alertname: NadcNisOutOfBand, exp_alerts: []}
      - eval_time: 120s
        alertname: NadcNisOutOfBand
        exp_alerts:
          - exp_labels: {robot: "1", severity: warning}
            exp_annotations:
              summary: "robot 1: estimator inconsistent (mean NIS 10 over 30 s, band 1.0-3.4)"

  # A filter that claims too little: NIS 0.5 on average is below the band too.
  - interval: 2s
    input_series:
      - series: 'nadc_diagnostics_samples_total{robot="1"}'
        values: '0+40x60'
      - series: 'nadc_nis_sum_total{robot="1"}'
        values: '0+20x60'
    alert_rule_test:
      - {eval_time: 30s, alertname: NadcNisOutOfBand, exp_alerts: []}
      - eval_time: 80s
        alertname: NadcNisOutOfBand
        exp_alerts:
          - exp_labels: {robot: "1", severity: warning}
            exp_annotations:
              summary: "robot 1: estimator inconsistent (mean NIS 0.5 over 30 s, band 1.0-3.4)"

  # 3 deadline misses at t = 6 s: the alert holds while they are within the last minute.
  - interval: 2s
    input_series:
      - series: 'nadc_deadline_missed_total{robot="1"}'
        values: '0 0 0 3+0x40'
    alert_rule_test:
      - {eval_time: 4s, alertname: NadcDeadlineMissed, exp_alerts: []}
      - eval_time: 8s
        alertname: NadcDeadlineMissed
        exp_alerts:
          - exp_labels: {robot: "1", severity: warning}
            exp_annotations:
              summary: "robot 1: 3 DDS deadline misses in the last minute"
      - {eval_time: 70s, alertname: NadcDeadlineMissed, exp_alerts: []}

  # The monitor stops answering at t = 4 s: the alert fires once that held 10 s.
  - interval: 2s
    input_series:
      - series: 'up{job="nadc-monitor",instance="monitor:9464"}'
        values: '1 1 0 0 0 0 0 0 0 0 0'
    alert_rule_test:
      - {eval_time: 12s, alertname: NadcMonitorDown, exp_alerts: []}
      - eval_time: 14s
        alertname: NadcMonitorDown
        exp_alerts:
          - exp_labels: {job: nadc-monitor, instance: "monitor:9464", severity: critical}
            exp_annotations:
              summary: "the health monitor monitor:9464 does not answer its scrape"

  # Robot 4 STALE (3) from t = 4 s: the alert fires at once, with the data age, and resolves.
  - interval: 2s
    input_series:
      - series: 'nadc_robot_condition{robot="4"}'
        values: '0 0 3 3 0'
      - series: 'nadc_robot_data_age_seconds{robot="4"}'
        values: '0 0 6 8 0'
    alert_rule_test:
      - {eval_time: 2s, alertname: NadcRobotStale, exp_alerts: []}
      - eval_time: 6s
        alertname: NadcRobotStale
        exp_alerts:
          - exp_labels: {robot: "4", severity: critical}
            exp_annotations:
              summary: "robot 4: STALE, no data for 8 s"
      - {eval_time: 8s, alertname: NadcRobotStale, exp_alerts: []}

  # Robot 1's commands change writer once at t = 6 s (a restarted controller): the alert
  # holds while the change is within the last minute.
  - interval: 2s
    input_series:
      - series: 'nadc_controller_owner_changes_total{robot="1"}'
        values: '0 0 0 1+0x40'
    alert_rule_test:
      - {eval_time: 4s, alertname: NadcControllerOwnerChanged, exp_alerts: []}
      - eval_time: 8s
        alertname: NadcControllerOwnerChanged
        exp_alerts:
          - exp_labels: {robot: "1", severity: warning}
            exp_annotations:
              summary: "robot 1: its commands came from another controller in the last minute (1 owner changes)"
      - {eval_time: 70s, alertname: NadcControllerOwnerChanged, exp_alerts: []}
