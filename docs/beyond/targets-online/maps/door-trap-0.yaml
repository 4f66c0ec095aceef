name: door-trap-0
size:
- 10.0
- 10.0
target:
- 4.078
- 8.5
target_radius: 0.3
obstacles:
- type: rectangle
  min:
  - 0.0
  - 4.9
  max:
  - 3.997
  - 5.1
- type: rectangle
  min:
  - 4.159
  - 4.9
  max:
  - 6.639
  - 5.1
- type: rectangle
  min:
  - 7.199
  - 4.9
  max:
  - 10.0
  - 5.1
