%YAML:1.0
---)YAML:1.0
--
-Ëimage_wimage_