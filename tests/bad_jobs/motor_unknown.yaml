motor: dipol
