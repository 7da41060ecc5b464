# tests of system/ are added as they land
