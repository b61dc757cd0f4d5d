# troupe-tune: timer tuned on env3: mean of util_at:3600
# over 3 seeds per world; candidate 69 of 204, 100.00
# (the study's parameters: 88.07 on the same seeds). docs/TUNING.md
timer:
  alarm_steps:
    red: 1214
    green: 3347
    blue: 5592
# troupe-tune: probabilistic tuned on env3: mean of util_at:3600
# over 3 seeds per world; candidate 203 of 208, 82.58
# (the study's parameters: 29.07 on the same seeds). docs/TUNING.md
probabilistic:
  p_ignore:
    red: 0.13535441391871583
    green: 0.3455176925855144
    blue: 0.23404449734085195
  p_drop:
    red: 0.00714457974533033
    green: 0.021308690727348818
    blue: 0.06917734168513913
