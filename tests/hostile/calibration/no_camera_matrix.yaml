%YAML:1.0
---
image_width: 160
image_height: 120
