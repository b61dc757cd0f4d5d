# troupe-tune: timer tuned on env2: mean of util_at:3600
# over 3 seeds per world; candidate 129 of 204, 98.63
# (the study's parameters: 72.35 on the same seeds). docs/TUNING.md
timer:
  alarm_steps:
    red: 987
    green: 3289
    blue: 5512
# troupe-tune: probabilistic tuned on env2: mean of util_at:3600
# over 3 seeds per world; candidate 135 of 208, 89.94
# (the study's parameters: 86.67 on the same seeds). docs/TUNING.md
probabilistic:
  p_ignore:
    red: 0.11918413268503866
    green: 0.22284376719438959
    blue: 0.19483873351058734
  p_drop:
    red: 0.0007526414246033057
    green: 0.08676068695318656
    blue: 0.16696821095099612
