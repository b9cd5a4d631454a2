# The sun's position seen from a camera, as a model that sees the sun (+sun) takes it.
Header header                     # the time it holds for, and the camera's frame_id
float64 elevation                 # degrees above the horizon
float64 azimuth                   # degrees from the camera's heading, counter-clockwise (to its left): 0 ahead, 180 behind
