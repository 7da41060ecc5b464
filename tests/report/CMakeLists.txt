# tests of report/ are added as they land
