# a parameter file
preset: cave
search_margin: 0.3
floor_check: off
sampling_density: 120
