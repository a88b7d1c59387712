# The smallest campaign: every rule of the workflow on a few tiny runs (CI runs it).
profile: smoke
campaigns: [smoke, preparation]
