"""What an eavesdropper learns from intercepted qubits. No ROS."""
