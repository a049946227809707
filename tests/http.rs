//! The real server on a random port.

use pomdp_coder::http::Application;

use crate::support;

#[tokio::test]
async fn the_server_answers_its_health_check() {
    let app = Application::build(support::config(), "127.0.0.1:0")
        .await
        .unwrap();
    let addr = app.local_addr().unwrap();
    let server = tokio::spawn(app.run());
    let response = reqwest::get(format!("http://{addr}/healthz"))
        .await
        .unwrap();
    assert_eq!(response.status(), 200);
    let body: serde_json::Value = response.json().await.unwrap();
    assert_eq!(body["status"], "ok");
    server.abort();
}
