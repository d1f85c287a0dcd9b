%YAML:1.0
---%YA;L:1.0
--
-
image_wimage_