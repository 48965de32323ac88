# The model's types as users write them (defaults, output sizes, quaternion order).
