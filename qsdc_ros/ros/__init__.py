"""The thin ROS 2 shell: message conversion, nodes, launcher. Only this package imports rclpy."""
