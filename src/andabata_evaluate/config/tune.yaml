# andabata_tune: the study's score of a trial (higher is better), over its tuning runs:
#   score = clean - ratio_weight * mean(max(0, path_length_ratio - 1) over the clean runs)
# where clean = the fraction of runs that reached every waypoint with no collision.
ratio_weight: 0.2       # [-] a 50 % detour costs as much as 10 % of the runs failing
tuning_seeds: [1, 99]   # [-] seeds trials may run on (README "Seeds": navigation tuning)
test_seeds: [300, 999]  # [-] seeds the best parameters are tested on (never in a trial)
