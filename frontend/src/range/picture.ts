// The range image as a picture, for the export panel: the range panel (whose worker owns the canvas)
// provides it.

let source: (() => Promise<Blob | null>) | null = null;

export function providePicture(fn: () => Promise<Blob | null>): void {
  source = fn;
}

/** The range image as shown, as PNG (null before any image, or without a range panel). */
export function rangePicture(): Promise<Blob | null> {
  return source ? source() : Promise.resolve(null);
}
