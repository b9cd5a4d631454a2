"""Deploy stage: out to the boat (model files, lookup tables, the ROS node, the teaching UI).

Nothing ships here yet; see the project's issues for what is planned.
"""
