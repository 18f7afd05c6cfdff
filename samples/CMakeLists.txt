# The generator that wrote the sample parts in this folder (run it to write them again).
