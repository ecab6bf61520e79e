# Spacecraft attitude problem modules (seed paper Section IV) are added here by later issues.
