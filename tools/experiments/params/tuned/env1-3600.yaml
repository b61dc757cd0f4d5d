# troupe-tune: timer tuned on env1: mean of util_at:3600
# over 5 seeds per world; candidate 173 of 400, 99.38
# (the study's parameters: 73.81 on the same seeds). docs/TUNING.md
timer:
  alarm_steps:
    red: 832
    green: 3440
    blue: 5517
# troupe-tune: probabilistic tuned on env1: mean of util_at:3600
# over 5 seeds per world; candidate 383 of 406, 86.76
# (the study's parameters: 62.81 on the same seeds). docs/TUNING.md
probabilistic:
  p_ignore:
    red: 0.15558306968470922
    green: 0.12293250888200108
    blue: 0.18075724483014094
  p_drop:
    red: 0.003122672388065784
    green: 0.031688973410554724
    blue: 0.08643699989783256
