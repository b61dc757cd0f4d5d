# troupe-tune: timer tuned on env1: mean of util_final
# over 5 seeds per world; candidate 173 of 400, 99.38
# (the study's parameters: 73.81 on the same seeds). docs/TUNING.md
timer:
  alarm_steps:
    red: 832
    green: 3440
    blue: 5517
# troupe-tune: probabilistic tuned on env1: mean of util_final
# over 5 seeds per world; candidate 110 of 127, 98.12
# (the study's parameters: 86.88 on the same seeds). docs/TUNING.md
probabilistic:
  p_ignore:
    red: 0.2673559891225338
    green: 0.33013235440968935
    blue: 0.32638295836854603
  p_drop:
    red: 0.014050991461461899
    green: 0.1386590800140192
    blue: 0.49402945248645247
