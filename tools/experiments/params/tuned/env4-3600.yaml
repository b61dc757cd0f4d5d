# troupe-tune: timer tuned on env4: mean of util_at:3600
# over 3 seeds per world; candidate 104 of 204, 90.14
# (the study's parameters: 58.37 on the same seeds). docs/TUNING.md
timer:
  alarm_steps:
    red: 131
    green: 1445
    blue: 4171
# troupe-tune: probabilistic tuned on env4: mean of util_at:3600
# over 3 seeds per world; candidate 130 of 208, 55.08
# (the study's parameters: 4.17 on the same seeds). docs/TUNING.md
probabilistic:
  p_ignore:
    red: 0.14959241796458747
    green: 0.18582953670324343
    blue: 0.20936558560460716
  p_drop:
    red: 0.0018849338279747435
    green: 0.01521740129007012
    blue: 0.04674371291906511
