# A half-sine bump, 5 cm high and 0.5 m long, on a flat road: a discrete event, for ISO
# 2631-1 clause 6.3's shock measures. Add base: {class: C} to lay it on a random road.
method: event
event:
  shape: bump              # bump (half sine) | cosine ((1 - cos)/2) | pothole | step
  height: 0.05             # [m]; a pothole's depth; a step may be negative (down)
  length: 0.5              # along the road [m]; a step's ramp
  start: 200               # the front wheel meets it after driving this far [m]: after the
                           # default 5 s transient up to 144 km/h
dx: 0.01                   # profile sample spacing [m]
