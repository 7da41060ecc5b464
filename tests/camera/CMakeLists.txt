# tests of camera/ are added as they land
