"""The gateway to tqdm: the sweep's progress bar, with jobs done, failed and time left."""
import sys

from tqdm import tqdm


class Progress:
    def __init__(self, total, enabled=True):
        self.done = self.failed = 0
        self.bar = tqdm(total=total, unit="job", disable=not enabled, file=sys.stderr, dynamic_ncols=True,
                        bar_format="{l_bar}{bar}| {n_fmt}/{total_fmt} [{elapsed}<{remaining}{postfix}]")
        self._postfix()

    def _postfix(self):
        self.bar.set_postfix_str(f"done {self.done}, failed {self.failed}", refresh=False)

    def finished(self, status):
        if status == "done":
            self.done += 1
        else:
            self.failed += 1
        self._postfix()
        self.bar.update(1)

    def write(self, text):
        self.bar.write(text, file=sys.stderr)

    def close(self):
        self.bar.close()
