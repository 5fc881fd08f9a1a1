# andabata_tune's default search space: parameters of andabata_navigation/config/navigation.yaml
# as NODE/NAME: [low, high] (uniform; units as there). A name that navigation.yaml does not have,
# or that is not a number there, is refused before any run.
reactive_navigator/k1: [0.0, 0.6]                 # [-] heading difference, eq. (9)
reactive_navigator/k2: [0.0, 0.6]                 # [-] previous-direction difference, eq. (9)
reactive_navigator/k3: [0.3, 2.0]                 # [-] sector's own clear cells, eq. (10)
reactive_navigator/k4: [0.0, 1.0]                 # [-] neighbours' clear cells, eq. (10)
steering_node/g: [0.5, 2.0]                       # [1/s] heading gain, eq. (11)
reactive_navigator/footprint_padding: [0.0, 0.2]  # [m] corridor padding
reactive_navigator/clearance_reach: [1.5, 4.0]    # [m] obstacle points closer than this block
