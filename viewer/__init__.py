"""The interactive viewer and the demonstration video: the real-time pipeline on screen.

``viewer.text`` draws captions and the on-screen line into images; the viewer and the video
build on the same pipeline as ``waterbench render realtime``.
"""
