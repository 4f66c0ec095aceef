name: clutter-0
size:
- 10.0
- 10.0
target:
- 8.5
- 8.5
target_radius: 0.3
obstacles:
- type: circle
  center:
  - 3.462
  - 3.313
  radius: 0.407
- type: circle
  center:
  - 3.49
  - 6.872
  radius: 0.219
- type: circle
  center:
  - 2.184
  - 8.429
  radius: 0.362
- type: circle
  center:
  - 5.935
  - 2.622
  radius: 0.468
- type: circle
  center:
  - 6.299
  - 6.514
  radius: 0.495
- type: circle
  center:
  - 1.969
  - 4.779
  radius: 0.327
- type: circle
  center:
  - 4.65
  - 7.235
  radius: 0.268
- type: circle
  center:
  - 6.548
  - 3.961
  radius: 0.278
- type: circle
  center:
  - 0.859
  - 1.658
  radius: 0.343
- type: circle
  center:
  - 8.434
  - 6.568
  radius: 0.39
- type: circle
  center:
  - 0.842
  - 5.564
  radius: 0.3
- type: circle
  center:
  - 4.804
  - 1.23
  radius: 0.426
- type: circle
  center:
  - 8.481
  - 3.713
  radius: 0.238
- type: circle
  center:
  - 7.627
  - 5.504
  radius: 0.203
- type: polygon
  points:
  - - 2.425
    - 6.549
  - - 2.28
    - 6.626
  - - 1.747
    - 6.196
  - - 2.363
    - 5.867
- type: polygon
  points:
  - - 5.865
    - 5.201
  - - 5.211
    - 5.347
  - - 5.075
    - 5.157
  - - 5.349
    - 4.601
- type: polygon
  points:
  - - 6.019
    - 8.878
  - - 5.716
    - 8.989
  - - 5.32
    - 8.389
  - - 5.986
    - 8.197
- type: polygon
  points:
  - - 9.238
    - 2.162
  - - 8.738
    - 2.188
  - - 8.504
    - 1.144
  - - 9.38
    - 1.113
- type: polygon
  points:
  - - 7.914
    - 2.648
  - - 7.326
    - 2.941
  - - 7.142
    - 2.743
  - - 7.712
    - 2.229
- type: polygon
  points:
  - - 4.475
    - 9.188
  - - 3.976
    - 9.31
  - - 3.971
    - 8.469
  - - 4.42
    - 8.537
