// Runs before anything else: any script error turns into a red banner and the page title
// "rearrange view: error: ...", which the browser tests look for.
window.rearrangeError = function (message) {
  document.title = 'rearrange view: error: ' + message;
  var banner = document.getElementById('error');
  if (banner) {
    banner.hidden = false;
    banner.textContent = 'Viewer error: ' + message;
  }
};
window.addEventListener('error', function (event) {
  window.rearrangeError((event.message || 'script error') +
                        (event.lineno ? ' (line ' + event.lineno + ')' : ''));
});
window.addEventListener('unhandledrejection', function (event) {
  window.rearrangeError(String(event.reason));
});
