"""The eavesdropper: intercept-resend attackers, attacks on captured channel traffic, the capture of an in-process
run, how well check pairs detect her, and the single-qubit experiment. No ROS."""
