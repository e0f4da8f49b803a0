"""history.csv of a coupled run as rows of numbers (the `limit` column and empty cells stay
text), shared by the integration tests that launch flexdie-coupler."""
import csv
import os


def read_history(folder):
    with open(os.path.join(folder, "history.csv")) as f:
        return [{k: (float(v) if k != "limit" and v != "" else v) for k, v in r.items()}
                for r in csv.DictReader(f)]
