"""The study's progress bar (rich, on stderr): what is running now, how much is left and how
many renders failed (a failed render also counts the comparisons it leaves out as done).

Example::

    >>> with StudyProgress(3) as progress:
    ...     progress.start("reference pool seed 0")
    ...     progress.finish("reference pool seed 0")
"""

from __future__ import annotations

from rich.console import Console
from rich.progress import (
    BarColumn,
    MofNCompleteColumn,
    Progress,
    SpinnerColumn,
    TextColumn,
    TimeElapsedColumn,
    TimeRemainingColumn,
)


class StudyProgress:
    def __init__(self, total: int, enabled: bool = True):
        self.total = total
        self.done = 0
        self.failed = 0
        self.running: list[str] = []
        self.enabled = enabled and total > 0
        self._progress = None
        self._task = None

    def __enter__(self):
        if self.enabled:
            self._progress = Progress(
                SpinnerColumn(), BarColumn(), MofNCompleteColumn(), TimeElapsedColumn(),
                TextColumn("eta"), TimeRemainingColumn(), TextColumn("{task.description}"),
                console=Console(stderr=True), transient=False)
            self._progress.__enter__()
            self._task = self._progress.add_task(self._describe(), total=self.total)
        return self

    def __exit__(self, *exc):
        if self._progress is not None:
            self._progress.__exit__(*exc)
        return False

    def start(self, label: str) -> None:
        self.running.append(label)
        self._update()

    def finish(self, label: str) -> None:
        if label in self.running:
            self.running.remove(label)
        self.done += 1
        self._update(advance=1)

    def fail(self, label: str, skipped: int = 0) -> None:
        """``label`` failed; ``skipped`` comparisons and budgets that needed it are left out."""
        if label in self.running:
            self.running.remove(label)
        self.failed += 1
        self.done += 1 + skipped
        self._update(advance=1 + skipped)

    def _describe(self) -> str:
        left = self.total - self.done
        now = "; ".join(self.running[:3]) or "waiting"
        more = f" (+{len(self.running) - 3})" if len(self.running) > 3 else ""
        failed = f" | {self.failed} failed" if self.failed else ""
        return f"{left} left | {now}{more}{failed}"

    def _update(self, advance: int = 0) -> None:
        if self._progress is not None:
            self._progress.update(self._task, advance=advance, description=self._describe())
