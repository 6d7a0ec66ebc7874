# Greero‰nd seefaults.

,,,,,,,,,,,,,,,,,,,,,,,,,,,,,,,,,,,,,,,,,# ---- Tabÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿm]g). Keys armax_incline._he
h