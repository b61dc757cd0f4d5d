# troupe-tune: timer tuned on env1, env2, env3, env4: mean of util_at:3600
# over 3 seeds per world; candidate 86 of 106, 93.74
# (the study's parameters: 74.49 on the same seeds). docs/TUNING.md
timer:
  alarm_steps:
    red: 877
    green: 3218
    blue: 5983
# troupe-tune: probabilistic tuned on env1, env2, env3, env4: mean of util_at:3600
# over 3 seeds per world; candidate 86 of 100, 58.49
# (the study's parameters: 50.29 on the same seeds). docs/TUNING.md
probabilistic:
  p_ignore:
    red: 0.03031422860104699
    green: 0.08583006413294075
    blue: 0.23044399503795354
  p_drop:
    red: 0.008081818192234594
    green: 0.031793697671387816
    blue: 0.05897981051406863
