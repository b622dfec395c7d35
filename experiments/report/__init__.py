"""What a study's results become: figures, Markdown and LaTeX tables, the paper table, and the
outputs of a tune."""
