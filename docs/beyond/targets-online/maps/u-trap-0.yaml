name: u-trap-0
size:
- 10.0
- 10.0
target:
- 8.8
- 4.581
target_radius: 0.3
obstacles:
- type: rectangle
  min:
  - 6.3
  - 2.539
  max:
  - 6.5
  - 6.622
- type: rectangle
  min:
  - 3.899
  - 6.422
  max:
  - 6.5
  - 6.622
- type: rectangle
  min:
  - 3.899
  - 2.539
  max:
  - 6.5
  - 2.739
