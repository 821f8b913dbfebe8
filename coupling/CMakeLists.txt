# Rigid bodies and fluid-solid coupling (issue 3). Empty until then.
