"""Recordings: rosbag2 (Jazzy) bag directories (``metadata.yaml`` beside ``<name>_0.mcap``) and bare MCAP files.

``mcap_writer`` writes an MCAP file as rosbag2 does, ``bag_dir`` the bag
directory around it (and finds the files of a recording), ``mcap_reader`` reads
either back as far as it is intact, ``errors`` says what a path given as a
recording is not.
"""
