# fault_injector.test: sim seconds since the test's clock started
- {action: drop, topic: gps/fix, start: 1.0, duration: 1.0}
- {action: corrupt, topic: gps/fix, start: 3.0, duration: 1.0, field: latitude, value: 91.0}
- {action: corrupt, topic: gps/fix, start: 3.0, duration: 1.0, field: altitude, value: nan}
- {action: delay, topic: imu/data, start: 1.0, duration: 2.0, delay: 0.5}
- {action: kill, node: /victim, start: 2.0}
