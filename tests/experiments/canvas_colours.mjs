// What both browser tests count in a page's 3D canvas: orange-ish (person A) and blue-ish
// (person B) pixels. Passed to page.evaluate, so it runs in the page.
export function colourPixels() {
  const c = document.getElementById('view3d');
  const copy = document.createElement('canvas');
  copy.width = c.width, copy.height = c.height;
  const g = copy.getContext('2d');
  g.drawImage(c, 0, 0);
  const d = g.getImageData(0, 0, c.width, c.height).data;
  let a = 0, b = 0;
  for (let i = 0; i < d.length; i += 4) {
    const [r, gr, bl] = [d[i], d[i + 1], d[i + 2]];
    if (r > gr + 50 && r > bl + 70) ++a;
    else if (bl > r + 60 && bl > gr + 20) ++b;
  }
  return {a, b};
}

// Both people drawn in the page's canvas (over 200 pixels of each colour): the counts in
// result.pixels, a problem for each one missing.
export async function checkBothDrawn(page, result, problems) {
  result.pixels = await page.evaluate(colourPixels);
  if (!(result.pixels.a > 200)) problems.push('person A (orange) not drawn: ' + result.pixels.a);
  if (!(result.pixels.b > 200)) problems.push('person B (blue) not drawn: ' + result.pixels.b);
}
