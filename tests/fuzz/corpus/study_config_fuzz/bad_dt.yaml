sim:
  dt_s: 0
