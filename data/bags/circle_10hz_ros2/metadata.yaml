rosbag2_bagfile_information:
  version: 5
  storage_identifier: sqlite3
  duration:
    nanoseconds: 89900000000
  starting_time:
    nanoseconds_since_epoch: 1700000000000000000
  message_count: 900
  topics_with_message_count:
    - topic_metadata:
        name: /drone/pose
        type: geometry_msgs/msg/PoseStamped
        serialization_format: cdr
        offered_qos_profiles: ""
      message_count: 900
  compression_format: ""
  compression_mode: ""
  relative_file_paths:
    - circle_10hz_ros2_0.db3
  files:
    - path: circle_10hz_ros2_0.db3
      starting_time:
        nanoseconds_since_epoch: 1700000000000000000
      duration:
        nanoseconds: 89900000000
      message_count: 900
