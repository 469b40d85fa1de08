# The vehicle plant: its own library above the component models, below dp/, controllers/ and design/,
# so the build enforces that the DP problems and the strategies share one physics.
hhv_add_module(plant DEPENDS hhv_core)
