%YAML:1.0
---%YAML:1.0
--
-
image_wimage_