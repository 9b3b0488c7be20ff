// A panel's view of something the server computes on request (the run's summary, the truth beside the
// vision): fetched again when what it depends on changes, but only while the panel is shown (and once
// when it is shown again), at most one request at a time, the newest key winning.

export class Refresher<T> {
  private key = "";
  private fetchedKey = "";
  private inFlight = false;

  constructor(private root: HTMLElement, private load: () => Promise<T>, private show: (value: T) => void,
    private fail: (e: Error) => void) {}

  /** What the view depends on changed to `key`. */
  changed(key: string): void {
    this.key = key;
    this.maybe();
  }

  /** The panel was shown. */
  shown(): void {
    this.maybe();
  }

  private maybe(): void {
    if (this.root.hidden || this.inFlight || this.key === this.fetchedKey || !this.key) return;
    const key = this.key;
    this.inFlight = true;
    this.load().then((v) => { this.fetchedKey = key; this.show(v); }, (e: Error) => { this.fetchedKey = key; this.fail(e); })
      .finally(() => { this.inFlight = false; this.maybe(); });
  }
}
